"""Neural models: the STL encoder E_STL and the auxiliary networks of its pre-training."""

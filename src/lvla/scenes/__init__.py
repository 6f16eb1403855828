"""Randomized warehouse scenes: environments of axis-aligned boxes, six NL navigation tasks per environment.

Library side of the ``scenes`` stage; it knows nothing of params.yaml or DVC. Typical use::

    spec = SceneConfig.from_params(params.scenes)                       # lvla.scenes.model
    warehouses = [generate_warehouse(i, spec, rng_for(seed, "scenes", i)) for i in range(10)]  # .warehouse
    tasks = [t for w in warehouses for t in make_tasks(w, rng_for(seed, "scenes", "tasks", w.env_id))]  # .tasks
    envs_table(warehouses), tasks_table(tasks)                          # .tables -> Parquet
    warehouse_mjcf(warehouses[0], extra_worldbody=drone_xml)            # .mjcf -> MuJoCo

See :mod:`lvla.scenes.model` for the coordinate conventions (metres, world frame, z up, floor z = 0).
"""

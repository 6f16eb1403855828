"""`lvla demo`: fly a trained policy on a formula of one's own and watch the flight as a video."""

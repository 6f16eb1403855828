# The twelfth sitting's harness: H the fresh-clone run (its artifacts), G the screens' outputs.
export H=${H:-/tmp/final12} G=${G:-/tmp/g51}
source $H/.venv/bin/activate
export MUJOCO_GL=egl PYTHONPATH=$H/src PREFECT_HOME=$H/.prefect MLFLOW_DISABLE_TELEMETRY=true
export PREFECT_SERVER_ANALYTICS_ENABLED=false PREFECT_LOGGING_LEVEL=WARNING

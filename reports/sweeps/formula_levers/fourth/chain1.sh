#!/bin/bash
set -e
bash /tmp/screens/prep.sh > /tmp/screens/prep.log 2>&1
SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh m10 /tmp/screens/ov/m10.yaml
SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh ns15 /tmp/screens/ov/ns15.yaml

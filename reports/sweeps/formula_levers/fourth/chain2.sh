#!/bin/bash
set -e
SKIP_SUPERVISION=1 SFT_FROM=m10 bash /tmp/screens/screen.sh m10fw50s600 /tmp/screens/ov/m10fw50s600.yaml logic
SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh c48m10 /tmp/screens/ov/c48m10.yaml

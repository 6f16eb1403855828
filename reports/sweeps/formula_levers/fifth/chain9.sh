#!/bin/bash
while pgrep -f chain8.sh > /dev/null; do sleep 10; done
grep -q "repro rc 0" /tmp/screens/chain8.log && bash /tmp/screens/cs4_sft.sh > /tmp/screens/cs4_sft.log 2>&1

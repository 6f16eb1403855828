#!/bin/bash
while [ ! -f /tmp/g50/base_evals.done ]; do sleep 5; done
/tmp/g50/tr.sh fw1 'lr: 3.0e-5, window_gap: 1.0, formula_weight: 1.0'
/tmp/g50/tr.sh fw4 'lr: 3.0e-5, window_gap: 1.0, formula_weight: 4.0'
touch /tmp/g50/q1.done
#!/bin/bash
while pgrep -f "pipeline/eval.py" > /dev/null; do sleep 5; done
/tmp/g50/sft.sh sw1 'swap_weight: 1.0, swap_margin: 0.02'
/tmp/g50/sft.sh sw5 'swap_weight: 5.0, swap_margin: 0.02'
touch /tmp/g50/q2.done
#!/bin/bash
while [ ! -f /tmp/g50/q3.done ]; do sleep 5; done
/tmp/g50/tr.sh fw50 'lr: 3.0e-5, window_gap: 1.0, formula_weight: 50.0'
/tmp/g50/sft.sh sw20 'swap_weight: 20.0, swap_margin: 0.05'
touch /tmp/g50/q4.done
#!/bin/bash
while [ ! -f /tmp/g50/q4.done ]; do sleep 5; done
source /tmp/screens/env.sh
python /tmp/g50/addb.py
/tmp/g50/tr.sh b_plain 'lr: 3.0e-5, window_gap: 1.0' logic_vla_b
python /tmp/g50/addb.py
/tmp/g50/tr.sh b_fw1 'lr: 3.0e-5, window_gap: 1.0, formula_weight: 1.0' logic_vla_b
touch /tmp/g50/q5.done
#!/bin/bash
while [ ! -f /tmp/g50/q5.done ]; do sleep 5; done
source /tmp/screens/env.sh
/tmp/g50/tr.sh fl50 'lr: 3.0e-5, window_gap: 1.0, flight_weight: 50.0'
python /tmp/g50/addb.py
/tmp/g50/tr.sh b_fl50 'lr: 3.0e-5, window_gap: 1.0, flight_weight: 50.0' logic_vla_b
touch /tmp/g50/q6.done
#!/bin/bash
while [ ! -f /tmp/g50/q6.done ]; do sleep 5; done
source /tmp/screens/env.sh
/tmp/g50/tr.sh lr1 'lr: 1.0e-5, window_gap: 1.0'
python /tmp/g50/addb.py
/tmp/g50/tr.sh b_lr1 'lr: 1.0e-5, window_gap: 1.0' logic_vla_b
touch /tmp/g50/q7.done

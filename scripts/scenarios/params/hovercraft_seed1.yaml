# The hovercraft of parameter_seed 1 as identified from its step tests IC#10-IC#13
# through the default camera (lockstep, seed 1):
#   scripts/experiment sysid_hovercraft --lockstep --out runs/sysid_h
#   build/bin/sysid runs/sysid_h   # writes runs/sysid_h/identified_hovercraft.yaml
model: hovercraft
p1: 1.50441869
p2: 2.45310028
p3: 0.396326802
p4: 0.144826449
p5: 1.0715447
p6: 2.73578424

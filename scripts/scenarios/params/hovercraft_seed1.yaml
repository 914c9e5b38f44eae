# The hovercraft of parameter_seed 1 as identified from its step tests IC#10-IC#13
# through the default camera (lockstep, seed 1):
#   scripts/experiment sysid_hovercraft --lockstep --out runs/sysid_h
#   build/bin/sysid runs/sysid_h   # writes runs/sysid_h/identified_hovercraft.yaml
model: hovercraft
p1: 1.47539184
p2: 2.39026762
p3: 0.390771665
p4: 0.160598917
p5: 1.18478617
p6: 2.04933538

# Default scenario (placeholder until the simulator issue fills it in).
units: mm
rig: rigs/chapter2007.yaml
backend: {name: sim}

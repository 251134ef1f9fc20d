# the trajectory is a device that never ends (/dev/zero: NUL bytes)
trajectory: /dev/zero
iterations: 2

"""Report test models with flexible beams: an isolated platform carrying an IMU on a bracket."""

ISOLATED_BRACKET = '''
# An isolated platform carrying an IMU on a damped aluminium bracket.
title = "isolated platform, IMU on a bracket"

[bodies.platform]
mass = "800 g"
centroid = ["-10 mm", "15 mm", 0]
inertia = ["6 kg*cm^2", "8 kg*cm^2", "7 kg*cm^2"]

[bodies.imu]
mass = "150 g"
centroid = ["100 mm", 0, "10 mm"]
inertia = ["0.9 kg*cm^2", "0.7 kg*cm^2", "0.8 kg*cm^2"]

[joints.isolators]
connects = ["platform", "base"]
[[joints.isolators.mounts]]
at = ["40 mm", "50 mm", "-20 mm"]
stiffness = ["200 N/mm", "250 N/mm", "400 N/mm"]
damping = ["30 N*s/m", "35 N*s/m", "50 N*s/m"]
travel = "4 mm"

[[joints.isolators.mounts]]
at = ["-60 mm", "50 mm", "-20 mm"]
stiffness = ["200 N/mm", "250 N/mm", "400 N/mm"]
damping = ["30 N*s/m", "35 N*s/m", "50 N*s/m"]
travel = "4 mm"

[[joints.isolators.mounts]]
at = ["40 mm", "-40 mm", "-20 mm"]
stiffness = ["200 N/mm", "250 N/mm", "400 N/mm"]
damping = ["30 N*s/m", "35 N*s/m", "50 N*s/m"]
travel = "4 mm"

[[joints.isolators.mounts]]
at = ["-60 mm", "-40 mm", "-20 mm"]
stiffness = ["200 N/mm", "250 N/mm", "400 N/mm"]
damping = ["30 N*s/m", "35 N*s/m", "50 N*s/m"]
travel = "4 mm"

[beams.bracket]
connects = ["platform", "imu"]
from = ["20 mm", 0, "10 mm"]
to = ["90 mm", 0, "10 mm"]
E = "70 GPa"
nu = 0.33
density = "2700 kg/m^3"
loss_factor = 0.02
section = {shape = "rectangle", width = "12 mm", height = "6 mm"}
'''

#: The same with an undamped steel whip on the IMU (a free end): its modes barely couple
#: to the isolators, so the shock (FFT route) cannot run on it.
WITH_UNDAMPED_WHIP = ISOLATED_BRACKET + '''
[beams.whip]
connects = ["imu", "free"]
from = ["100 mm", 0, "10 mm"]
to = ["100 mm", 0, "70 mm"]
E = "200 GPa"
nu = 0.3
density = "7850 kg/m^3"
section = {shape = "circle", diameter = "2 mm"}
'''

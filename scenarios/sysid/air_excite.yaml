# System identification, the robot held in the air: square-wave steps and a chirp on every leg
# joint around the stand posture (record/excitation.h), 16 s. Record it with
#   lipmwalk-sim scenarios/sysid/air_excite.yaml --out /tmp/air --record /tmp/air/record.csv
# and fit with lipmwalk-sysid (doc/sysid.md). Add a `robot_variation` map to simulate a robot
# with hidden parameters.
robot: nao_v6
controller: excite
fixed_base: true
physics_dt_s: 0.002     # the fit's replay step (src/sysid/sysid.h kReplayPhysicsStep_s)
duration_s: 16
seed: 1
noise: default

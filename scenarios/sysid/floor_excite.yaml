# System identification on the floor: the robot stands and holds 26 quasi-static postures (crouch
# levels, the CoM over each foot, forward and back, the torso pitched and rolled;
# record::FloorExcitation), 68.5 s. The holds show the encoder offsets and the IMU tilt through the
# torso angles and the FSRs' centre of pressure where the cost is smooth (doc/sysid.md). Record it
# with
#   lipmwalk-sim scenarios/sysid/floor_excite.yaml --out /tmp/floor --record /tmp/floor.csv
robot: nao_v6
controller: floor_excite
physics_dt_s: 0.002     # the fit's replay step (src/sysid/sysid.h kReplayPhysicsStep_s)
duration_s: 68.5
seed: 4
noise: default

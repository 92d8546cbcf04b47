f10: 4.0
inputs:
- /actuator_force
- /contact_forces
- /joint_states
params_file: config/hand.yaml
workpiece: sphere

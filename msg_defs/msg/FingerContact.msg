# One point contact of one finger with the workpiece (the paper's S1..S4, force f1..f4).

# Contact locations along the finger, as in the paper.
uint8 CONTACT_S1 = 1  # first link of the spherical mechanism (O2-O3), force f1
uint8 CONTACT_S2 = 2  # second link of the spherical mechanism (O4-O5), force f2
uint8 CONTACT_S3 = 3  # intermediate phalanx (O6-O7), force f3
uint8 CONTACT_S4 = 4  # distal phalanx (from O7), force f4

uint8 finger                     # finger index, 1..3
uint8 contact                    # contact index, 1..4 (CONTACT_S1..CONTACT_S4)
bool in_contact                  # true when the link touches the workpiece
float64 normal_force             # N, >= 0: magnitude of the normal force of the finger on the workpiece (0 when not in contact)
geometry_msgs/Point position     # m, hand frame: contact point (nominal point on the link when not in contact)
geometry_msgs/Vector3 normal     # unit vector, hand frame: direction of the force of the finger on the workpiece

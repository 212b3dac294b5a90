# Contact state of one foot.
string foot                    # foot link name
bool in_contact
float64 normal_force           # [N] total normal force on the foot (0 without contact)
geometry_msgs/Point point      # contact point in the header frame [m]
geometry_msgs/Vector3 normal   # unit contact normal, pointing from the terrain into the foot
float64 slip_speed             # [m/s] tangential speed of the foot at the contact point

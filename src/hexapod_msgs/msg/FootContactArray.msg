# Contact state of every foot, in leg order (config/robot.yaml), one message per control tick.
Header header                  # frame_id: odom
uint64 tick                    # the physics tick this describes
FootContact[] contacts

string target_id
float64 bearing          # [rad], relative to the robot's heading, in (-pi, pi]

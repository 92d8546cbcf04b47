"""The grasp-level verdict: net wrench on the part, force closure, Ferrari–Canny ε (numpy + scipy, no rclpy)."""

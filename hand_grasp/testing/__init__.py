"""What users import in their own tests (ROS isolation helpers; bag replay fixture comes with the bag issue)."""

"""The ROS map_server format: reading, writing, terrain layers, and fuzzing of its YAML."""

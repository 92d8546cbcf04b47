"""The Grasp action's core, without ROS: goals (validation, GripperCommand mapping), the phases of a goal
and its result, judged by stability_monitor's own verdict (monitor.core). hand_grasp.nodes.grasp_action
is its ROS edge in hand_sim."""

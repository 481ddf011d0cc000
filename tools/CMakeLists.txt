# Host tools: the bootstrap gait generator and the scenario runner's logger.
add_subdirectory(bootstrap_gaits)
add_subdirectory(scenario)

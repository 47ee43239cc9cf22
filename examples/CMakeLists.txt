# Examples arrive with the OMPL bridge (issue #4).

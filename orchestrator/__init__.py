"""The co-simulation master, in-process runner, results and plots (moorcosim_orchestrator)."""

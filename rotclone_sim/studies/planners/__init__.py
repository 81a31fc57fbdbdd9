"""The planners benchmark: plans (maps and series), physics runs, figures and tables."""

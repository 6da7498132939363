"""Co-simulation of the project's FMUs with fmpy as the master."""

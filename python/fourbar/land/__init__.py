"""`fourbar land`: a JSBSim aircraft landing on the four-bar gear units (issue 22)."""

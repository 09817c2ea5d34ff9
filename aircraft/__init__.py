"""The aircraft models as package data (JSBSim XML), found with importlib.resources
(``sim.plant.default_aircraft_root``): ``aircraft/yak54/`` is the scaled YAK-54 of the thesis
(see its README). No code."""

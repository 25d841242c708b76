"""The tong-demonstration simulator (``slipkit simulate``): what to simulate
(:mod:`~recognize.simulation.scenario`), one seeded realisation of it
(:mod:`~recognize.simulation.simulate`), and its parts: the motion, the wrench,
the sensors, the approach / release / wobble phases."""

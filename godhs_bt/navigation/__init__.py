"""Moving the base: routes on the robot's floor map, where the base can stand and turn, contacts
and the recovery motions.

Nothing here knows of py_trees or pybullet. The behaviours that drive the base
(``NavigateTo``, ``NavigateToCHPose``, ``Explore``) start work here, poll it and report; the
pybullet world and a real robot carry out the motions it asks for through the ``Base``
capability. What a route planner builds for a floor map (its lattice, the cells it reaches, the
routes it found) is kept by the caches of the session that asked (:mod:`godhs_bt.caches`), never
by this package.
"""

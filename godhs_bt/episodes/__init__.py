"""Search episodes in numbers: what one is, how one runs alone, where finished ones are kept.

* :mod:`~godhs_bt.episodes.targets`: target files (which object, which home, put where);
* :mod:`~godhs_bt.episodes.explored`: a home explored once, from which many searches start;
* :mod:`~godhs_bt.episodes.run`: one search episode, run to a record that never raises;
* :mod:`~godhs_bt.episodes.feasibility`: whether a search's target can be seen at all, the world's truth;
* :mod:`~godhs_bt.episodes.causes`: why a search that failed failed, its first cause;
* :mod:`~godhs_bt.episodes.store`: the finished records on disk, so that a rerun skips them;
* :mod:`~godhs_bt.episodes.pool`: the scheduler, and many episodes in local worker processes;
* :mod:`~godhs_bt.episodes.ray_pool`: the same on a Ray cluster;
* :mod:`~godhs_bt.episodes.sweep`: sweep files, the product of their axes as episodes;
* :mod:`~godhs_bt.episodes.figures`: the rates of a set of episodes with their intervals;
* :mod:`~godhs_bt.episodes.report`: a sweep's figures by any of its axes, trees compared in pairs.

``godhs-bt bench search`` (:mod:`godhs_bt.bench.search`) is built on them.
"""

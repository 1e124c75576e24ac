"""Search episodes in numbers: what one is, how one runs alone, where finished ones are kept.

* :mod:`~godhs_bt.episodes.targets`: target files (which object, which home, put where);
* :mod:`~godhs_bt.episodes.explored`: a home explored once, from which many searches start;
* :mod:`~godhs_bt.episodes.run`: one search episode, run to a record that never raises;
* :mod:`~godhs_bt.episodes.store`: the finished records on disk, so that a rerun skips them;
* :mod:`~godhs_bt.episodes.pool`: many episodes in parallel worker processes.

``godhs-bt bench search`` (:mod:`godhs_bt.bench.search`) is built on them.
"""

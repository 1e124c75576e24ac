"""The reasoning layer: structured, schema-validated queries to a language model (or the offline prior).

Nothing here knows of behaviour trees or of pybullet: a query goes in, a
validated answer over the query's candidates comes out, with every attempt
recorded for the episode log.
"""

"""Structured prompts and JSON schemas of the reasoning layer (``godhs_bt.prompts``), as package data."""

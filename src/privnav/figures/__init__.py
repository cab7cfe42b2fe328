"""Figures: ``plots`` turns data into matplotlib figures; ``pictures`` writes PNG files of hashes
and rooms for people to look at.
"""

"""Evaluation: validation from K starts, the held-out suite, intervals for few seeds and rooms,
and why rooms fail (room factors).
"""

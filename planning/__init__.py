"""Offline trajectory generation: gaits, LIPM preview control, footsteps, leg IK."""

"""Retargeting: MANO hand joints -> robot hand joints + base pose (eq. 2), then arm IK."""

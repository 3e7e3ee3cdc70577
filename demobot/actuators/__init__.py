"""Joint actuator models (registry ``actuator``): PD position control turned into motor torques."""

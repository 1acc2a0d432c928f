"""hapsal.torque"""

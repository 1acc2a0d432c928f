"""hapsal.hri"""

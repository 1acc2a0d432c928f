"""hapsal.classification"""

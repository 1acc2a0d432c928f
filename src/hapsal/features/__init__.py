"""hapsal.features"""

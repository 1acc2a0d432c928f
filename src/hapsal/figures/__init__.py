"""hapsal.figures"""

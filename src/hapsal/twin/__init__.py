"""hapsal.twin"""

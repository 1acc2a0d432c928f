"""hapsal.statistics"""

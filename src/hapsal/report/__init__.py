"""hapsal.report"""

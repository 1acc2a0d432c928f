"""hapsal.segmentation"""

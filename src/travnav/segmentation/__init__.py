"""travnav.segmentation"""

"""animallift.evaluate"""

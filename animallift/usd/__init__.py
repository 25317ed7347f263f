"""animallift.usd"""

"""animallift.train"""

"""osmofilm: osmotic biofilm spreading on soft substrates (Pietz, John & Thiele)."""
__version__ = "0.1.0"

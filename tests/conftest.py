"""Test-session settings: the NLP cache (symfold.cache) lives in a temporary folder, not the user's."""
import os
import tempfile

os.environ["SYMFOLD_CACHE_DIR"] = tempfile.mkdtemp(prefix="symfold-test-cache-")
os.environ.pop("SYMFOLD_CACHE_COMPILE", None)

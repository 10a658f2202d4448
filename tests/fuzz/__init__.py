"""The generative fuzzer: strategies that write well-formed problem files
(strategies.py) and a forked, time-limited runner (runner.py)."""

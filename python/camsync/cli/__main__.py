"""python -m camsync.cli"""

from .main import main

main()

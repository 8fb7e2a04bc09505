import sys

from reactive_gest.cli import main

if __name__ == "__main__":
    sys.exit(main())

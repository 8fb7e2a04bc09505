import sys

from reactive_gest.cli import main

sys.exit(main())

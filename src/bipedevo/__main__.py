import sys

from bipedevo.cli import main

sys.exit(main())

# verification suites arrive with the physics plugins

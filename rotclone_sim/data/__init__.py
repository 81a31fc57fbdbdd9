"""Package data: the regression baseline; a wheel adds the checkout's scenes/ and assets/."""

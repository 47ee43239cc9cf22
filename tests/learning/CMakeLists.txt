# learning tests

# loader, conformance and CLI tests

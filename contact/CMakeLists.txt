# contact module arrives with issue 5 (see README.md)

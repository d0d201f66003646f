# geometry module arrives with issue 4 (see README.md)

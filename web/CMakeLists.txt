# The civetweb server: see the web server issue. Nothing here yet.

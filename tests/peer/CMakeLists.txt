# Peer tests (astrometry.net, source-extractor) are added with the renderer.

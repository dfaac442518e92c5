# DDS types are generated here at build time by fastddsgen (never committed).

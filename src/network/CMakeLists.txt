pipeclimb_library(network SOURCES network.cpp builder.cpp network_json.cpp route.cpp DEPS core standards)

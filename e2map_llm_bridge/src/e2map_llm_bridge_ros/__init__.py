"""ROS adapters of the E2Map language-model bridge (the library is e2map_llm_bridge, ROS-free).

Modules (see e2map_llm_bridge/README.md):

* params         -- read_settings(cls): a node's private parameters -> its settings dataclass;
                    bridge_config(settings, roles): the library's BridgeConfig of a node
* server_emotion -- score range (and the other emotion values) published by e2map_server
* msg_convert    -- sensor_msgs/Image, geometry_msgs, e2map_msgs <-> numpy arrays and dicts
"""

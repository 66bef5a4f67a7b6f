# Id -> label table of a segmentation image (sensor_msgs/Image 16UC1, one instance id per
# pixel). Published latched next to the image (e.g. camera/segmentation/labels); entry k
# describes pixels whose value is ids[k]. Pixels whose id is not listed carry no label
# (sky, nothing hit).
Header header
uint16[] ids       # instance ids as they appear in the image
string[] labels    # class label of each id (e.g. "chair", "floor", "wall"); several ids may share one
string[] names     # instance (body) name of each id (e.g. "chair_1"); empty strings if unknown
